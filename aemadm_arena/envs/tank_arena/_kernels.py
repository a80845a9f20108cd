"""The batched arena's compiled tick: :class:`.world.World` and the env's step, operation for operation.

Every function here mirrors one of :mod:`.world`, :mod:`.rules` or :mod:`.env` and keeps its order of
floating-point operations, so that arena ``i`` of a batch stays bit-equal to a pymunk arena: Python's
``min``/``max`` (first argument on ties), ``%`` and ``//`` (numba keeps Python's semantics), ``math.hypot``
(CPython's correctly rounded algorithm, :func:`hypot`, not libm's), and libm's ``sin``, ``cos``, ``tan``,
``atan2`` and ``sqrt`` (no fast-math, no vectorised math). The state lives in a few arrays, one row per
arena (the field indices below); :mod:`.batched` owns them and documents the layout.

The hot path of a tick (movement, the gunner, commands) is inlined by numba (``inline="always"``); what runs
rarely (hits, rams, walls, deaths, the bullets' geometry) is compiled once and called: inlined at every call
site it made the first compile take about 50 s, called it takes about 30 s, at the same speed.

Where pymunk answers a geometric query, the answer is computed from Robocode's rule it stands for:

* a bullet's victim: the robot whose closed box its path meets first, before the path's end (pymunk's
  segment query: a path that starts inside or on a box hits it at once, one that ends exactly on an edge
  is no hit), else the nearest box the path ends on (the world's closed-box rule); ties go to the lower
  index (pymunk: the order of its tree);
* a robot's contacts: every other living robot whose box overlaps its own, in index order (pymunk answers
  in the order of its spatial tree; only the first robot a mover is at fault against counts, and two at
  once is listed as the one deliberate difference on the env's page).
"""

from __future__ import annotations

import math

import numpy as np

from aemadm_arena._jit import kernel
from aemadm_arena._pcg64 import next_double, shuffle

# -- robot float fields (rf[n, r, :]) -------------------------------------------------------------
X, Y, HEADING, GUN, VEL, ENERGY, HEAT, DIST, TURN, GUN_TURN, FIRE = range(11)
SURVIVAL, LAST_SURVIVOR, BULLET_DAMAGE, BULLET_KILL, RAM_DAMAGE, RAM_KILL, BEFORE = range(11, 18)
N_RF = 18
# -- robot flags (ri[n, r, :], int8) --------------------------------------------------------------
ALIVE, OVER_DRIVING, IN_COLLISION, ACTIVE, MASKED, SCORED = range(6)
N_RI = 6
# -- arena ints (ai[n, :]) and floats (af[n, :]) --------------------------------------------------
TIME, INACTIVE_TURNS, OVER, WINNER, CONTESTED, CYCLES, N_BULLETS, ERROR, DEATHS = range(9)
N_AI = 9
INACTIVITY_ENERGY = 0
N_AF = 1
# -- bullets (bf[n, b, :], bi[n, b, :]) -----------------------------------------------------------
BX, BY, BLAST_X, BLAST_Y, BDX, BDY, BPOWER = range(7)
N_BF = 7
OWNER, BACTIVE = range(2)
N_BI = 2
# -- the step's events by robot (ev[n, r, :]) and reward components (comp[n, r, :]) ---------------
HITS, HIT_BY, RAMS, RAMMED_BY = range(4)
N_EV = 4
ATTACK, EVADE, AVOID = range(3)
# -- rules and settings (cfg float64, icfg int64) -------------------------------------------------
(
    C_WIDTH, C_HEIGHT, C_SIZE, C_HALF, C_MAX_VEL, C_ACCEL, C_DECEL, C_TURN_DEG, C_SLOWDOWN_DEG, C_GUN_RATE,
    C_MIN_POWER, C_MAX_POWER, C_RADIUS, C_COOLING, C_HIT_DAMAGE, C_HIT_BONUS, C_INACTIVITY_ENERGY, C_ZAP,
    C_SURVIVAL, C_LAST_SURVIVOR, C_BULLET_KILL, C_RAM_KILL, C_DISABLED, C_INITIAL_ENERGY, C_INITIAL_HEAT,
    C_DIAGONAL, C_MOVE, C_TURN_ANGLE, C_TWO_PI, C_DEG, C_HALF_PI,
) = range(31)  # fmt: skip
C_GUN_TURNS = 31  # v1's 9 gun-turn bins, radians, from here on
N_CFG = 40
(I_ROBOTS, I_BULLETS, I_FRIENDLY_FIRE, I_ACTION_TICKS, I_MAX_CYCLES, I_KEEP_DEAD, I_INACTIVITY_TIME, I_GUNNERS,
 I_VERSION) = range(9)  # fmt: skip
N_ICFG = 9
# paper_act[r]: 0 full actions, 1 paper actions (the shared gunner aims and fires), 2 paper actions, holding fire
PAPER, HOLDING = 1, 2
N_GUN_V1 = 9
NEAR_DELTA = 1e-5
ERROR_BULLETS = 1  # ai[n, ERROR]: more bullets in flight than the arena's slots (never with Robocode's rules)
FIRE_POWERS = (0.0, 1.0, 2.0, 3.0)
N_FIRE, N_GUN = 4, 3


# -- Python's arithmetic ---------------------------------------------------------------------------
@kernel(inline="always")
def pymin(a: float, b: float) -> float:
    return b if b < a else a


@kernel(inline="always")
def pymax(a: float, b: float) -> float:
    return b if b > a else a


@kernel(inline="always")
def _split(x: float) -> tuple[float, float]:
    t = x * 134217729.0  # Veltkamp's constant, 2**27 + 1
    high = t - (t - x)
    return high, x - high


@kernel(inline="always")
def _exact_square(x: float) -> tuple[float, float]:
    high, low = _split(x)
    p = high * high
    q = high * low + low * high
    z = p + q
    return z, p - z + q + low * low


@kernel(inline="always")
def _vector_norm(a: float, b: float, largest: float) -> float:
    scale = 1.0  # 2 ** -e for largest = f 2 ** e, f in [0.5, 1) (frexp's e), by exact halvings and doublings
    while largest * scale >= 1.0:
        scale *= 0.5
    while largest * scale < 0.5:
        scale *= 2.0
    csum, frac1, frac2 = 1.0, 0.0, 0.0
    for x in (a * scale, b * scale):
        high, low = _exact_square(x)
        total = csum + high
        frac2 += high - (total - csum)
        csum = total
        frac1 += low
    h = math.sqrt(csum - 1.0 + (frac1 + frac2))
    high, low = _exact_square(h)
    high, low = -high, -low
    total = csum + high
    frac2 += high - (total - csum)
    csum = total
    frac1 += low
    h += (csum - 1.0 + (frac1 + frac2)) / (2.0 * h)
    return h / scale


_DBL_MIN = 2.2250738585072014e-308
_TINY = 2.0**-1024  # below it CPython's frexp exponent is under -1023 and it rescales by DBL_MIN first


@kernel(inline="always")
def hypot(a: float, b: float) -> float:
    """CPython 3.11's ``math.hypot`` for two finite numbers (``vector_norm``: lossless scaling, exact
    squares, a compensated sum and one differential correction); libm's ``hypot`` rounds differently."""
    a, b = abs(a), abs(b)
    largest = b if b > a else a
    if largest == 0.0 or math.isinf(largest):
        return largest
    if largest < _TINY:
        return _DBL_MIN * _vector_norm(a / _DBL_MIN, b / _DBL_MIN, largest / _DBL_MIN)
    return _vector_norm(a, b, largest)


@kernel(inline="always")
def python_mod(x: float, y: float) -> float:
    """Python's ``x % y`` for ``y > 0``; within one period of 0 (nearly always here) without ``fmod``:
    ``fmod`` returns such an ``x`` exactly, and Python then adds ``y`` to a negative one and makes a zero
    positive."""
    if 0.0 < x < y:
        return x
    if -y <= x < 0.0:
        return x + y
    if x == 0.0:
        return 0.0
    return x % y


@kernel(inline="always")
def normal_absolute(angle: float, two_pi: float) -> float:
    angle = python_mod(angle, two_pi)
    return 0.0 if angle >= two_pi else angle


@kernel(inline="always")
def normal_relative(angle: float, two_pi: float, pi: float) -> float:
    return python_mod(angle + pi, two_pi) - pi


# -- Rules' movement -------------------------------------------------------------------------------
@kernel(inline="always")
def _max_velocity_for_distance(distance: float, cfg: np.ndarray) -> float:
    decel = cfg[C_DECEL]
    decel_time = pymax(1.0, math.ceil((math.sqrt((4.0 * 2.0 / decel) * distance + 1.0) - 1.0) / 2.0))
    decel_distance = (decel_time / 2.0) * (decel_time - 1.0) * decel
    return (decel_time - 1.0) * decel + (distance - decel_distance) / decel_time


@kernel(inline="always")
def _max_decel(speed: float, cfg: np.ndarray) -> float:
    decel_time = speed / cfg[C_DECEL]
    accel_time = 1.0 - decel_time
    return pymin(1.0, decel_time) * cfg[C_DECEL] + pymax(0.0, accel_time) * cfg[C_ACCEL]


@kernel(inline="always")
def _new_velocity_ahead(velocity: float, distance: float, cfg: np.ndarray) -> float:
    cap = cfg[C_MAX_VEL]
    goal = cap if math.isinf(distance) else pymin(_max_velocity_for_distance(distance, cfg), cap)
    if velocity >= 0:
        return pymax(velocity - cfg[C_DECEL], pymin(goal, velocity + cfg[C_ACCEL]))
    return pymax(velocity - cfg[C_ACCEL], pymin(goal, velocity + _max_decel(-velocity, cfg)))


@kernel(inline="always")
def new_velocity(velocity: float, distance: float, cfg: np.ndarray) -> float:
    if distance < 0:
        return -_new_velocity_ahead(-velocity, -distance, cfg)
    return _new_velocity_ahead(velocity, distance, cfg)


@kernel(inline="always")
def distance_to_stop(velocity: float, cfg: np.ndarray) -> float:
    """Rules.distance_to_stop. ``new_velocity(speed, 0)`` for ``speed >= 0`` is ``max(speed - decel, 0)``
    operation for operation (its goal, ``min(max_velocity_for_distance(0), cap)``, is exactly 0.0), so the
    loop runs on that."""
    distance, speed, decel = 0.0, abs(velocity), cfg[C_DECEL]
    while speed > 0:
        speed = pymax(speed - decel, 0.0)
        distance += speed
    return distance


@kernel(inline="always")
def turn_rate(velocity: float, cfg: np.ndarray) -> float:
    return (cfg[C_TURN_DEG] - cfg[C_SLOWDOWN_DEG] * abs(velocity)) * cfg[C_DEG]


# -- energy, death and score -------------------------------------------------------------------------
@kernel(inline="always")
def total(robot: np.ndarray) -> float:
    return (
        robot[SURVIVAL] + robot[LAST_SURVIVOR] + robot[BULLET_DAMAGE] + robot[BULLET_KILL] + robot[RAM_DAMAGE]
        + robot[RAM_KILL]
    )  # fmt: skip


@kernel()
def _lose_energy(rf: np.ndarray, ai: np.ndarray, af: np.ndarray, r: int, amount: float, activity: bool,
                 cfg: np.ndarray) -> None:  # fmt: skip
    if activity and amount > 0:
        af[INACTIVITY_ENERGY] += amount
        while af[INACTIVITY_ENERGY] >= cfg[C_INACTIVITY_ENERGY]:
            af[INACTIVITY_ENERGY] -= cfg[C_INACTIVITY_ENERGY]
            ai[INACTIVE_TURNS] = 0
    rf[r, ENERGY] -= amount
    if rf[r, ENERGY] < cfg[C_DISABLED]:
        rf[r, ENERGY] = 0.0
        rf[r, DIST] = 0.0
        rf[r, TURN] = 0.0


@kernel()
def _kill(rf: np.ndarray, ri: np.ndarray, ai: np.ndarray, r: int, deaths: np.ndarray) -> None:
    ai[INACTIVE_TURNS] = 0
    if ri[r, ALIVE]:
        ri[r, ALIVE] = 0
        rf[r, ENERGY] = 0.0
        rf[r, VEL] = 0.0
        deaths[ai[DEATHS]] = r
        ai[DEATHS] += 1


@kernel()
def _kill_bonus(dd: np.ndarray, team: np.ndarray, scorer: int, victim: int, share: float) -> float:
    acc = 0.0
    for r in range(team.size):
        if team[r] == team[scorer]:
            acc += dd[r, victim]
    return share * acc


# -- one tick ----------------------------------------------------------------------------------------
@kernel(inline="always")
def _fire(rf, ri, ai, af, bf, bi, cfg, icfg) -> None:
    for r in range(icfg[I_ROBOTS]):
        request = rf[r, FIRE]
        rf[r, FIRE] = 0.0
        if request <= 0 or not ri[r, ALIVE] or rf[r, HEAT] > 0 or rf[r, ENERGY] == 0:
            continue
        power = pymin(rf[r, ENERGY], pymin(pymax(request, cfg[C_MIN_POWER]), cfg[C_MAX_POWER]))
        _lose_energy(rf, ai, af, r, power, True, cfg)
        rf[r, HEAT] += 1.0 + power / 5.0
        b = ai[N_BULLETS]
        if b >= icfg[I_BULLETS]:
            ai[ERROR] = ERROR_BULLETS
            return
        ai[N_BULLETS] = b + 1
        speed = 20.0 - 3.0 * power
        heading = rf[r, GUN]
        bf[b, BDX] = speed * math.sin(heading)
        bf[b, BDY] = speed * math.cos(heading)
        bf[b, BX] = bf[b, BLAST_X] = rf[r, X]
        bf[b, BY] = bf[b, BLAST_Y] = rf[r, Y]
        bf[b, BPOWER] = power
        bi[b, OWNER] = r
        bi[b, BACTIVE] = 1


@kernel()
def _box_entry(x0: float, y0: float, x1: float, y1: float, left: float, bottom: float, right: float,
               top: float) -> float:  # fmt: skip
    """The world's ``_closed_box_entry`` (Liang-Barsky); -1.0 for a miss."""
    t_in, t_out = 0.0, 1.0
    for axis in range(2):
        if axis == 0:
            start, delta, low, high = x0, x1 - x0, left, right
        else:
            start, delta, low, high = y0, y1 - y0, bottom, top
        if delta == 0.0:
            if not low <= start <= high:
                return -1.0
            continue
        a, b = (low - start) / delta, (high - start) / delta
        if b < a:
            a, b = b, a
        t_in, t_out = pymax(t_in, a), pymin(t_out, b)
        if t_in > t_out:
            return -1.0
    return t_in


@kernel()
def _victim(rf, ri, team, b, bf, bi, cfg, icfg) -> int:
    owner = bi[b, OWNER]
    x0, y0, x1, y1 = bf[b, BLAST_X], bf[b, BLAST_Y], bf[b, BX], bf[b, BY]
    half = cfg[C_SIZE] / 2
    crossed, crossed_t = -1, 2.0
    touched, touched_t = -1, 2.0
    for r in range(icfg[I_ROBOTS]):
        if r == owner or not ri[r, ALIVE] or (team[r] == team[owner] and not icfg[I_FRIENDLY_FIRE]):
            continue
        left, bottom, right, top = rf[r, X] - half, rf[r, Y] - half, rf[r, X] + half, rf[r, Y] + half
        t = _box_entry(x0, y0, x1, y1, left, bottom, right, top)
        if t < 0.0:
            continue
        if t < 1.0 and t < crossed_t:  # pymunk's first hit (its alpha must be below 1)
            crossed, crossed_t = r, t
        if t < touched_t:  # the world's closed-box rule, for a path that only ends on an edge
            touched, touched_t = r, t
    return crossed if crossed >= 0 else touched


@kernel()
def _segments_intersect(bf: np.ndarray, b: int, o: int) -> bool:
    x1, y1, x2, y2 = bf[o, BLAST_X], bf[o, BLAST_Y], bf[o, BX], bf[o, BY]
    x3, y3, x4, y4 = bf[b, BLAST_X], bf[b, BLAST_Y], bf[b, BX], bf[b, BY]
    dx13, dx21, dx43 = x1 - x3, x2 - x1, x4 - x3
    dy13, dy21, dy43 = y1 - y3, y2 - y1, y4 - y3
    dn = dy43 * dx21 - dx43 * dy21
    if dn == 0:
        return False
    ua = (dx43 * dy13 - dy43 * dx13) / dn
    ub = (dx21 * dy13 - dy21 * dx13) / dn
    return 0 <= ua <= 1 and 0 <= ub <= 1


@kernel(inline="always")
def _update_bullets(rf, ri, ai, af, bf, bi, dd, team, ev, comp, rng, order, deaths, cfg, icfg) -> None:
    n = ai[N_BULLETS]
    if n == 0:
        return
    radius, w, h = cfg[C_RADIUS], cfg[C_WIDTH], cfg[C_HEIGHT]
    box = cfg[C_SIZE] / 2 + 1.0
    if n >= 2:
        shuffle(rng, order, n)
    else:
        order[0] = 0
    for k in range(n):
        b = order[k]
        if not bi[b, BACTIVE]:
            continue
        x0, y0 = bf[b, BX], bf[b, BY]
        bf[b, BLAST_X], bf[b, BLAST_Y] = x0, y0
        x1 = x0 + bf[b, BDX]
        y1 = y0 + bf[b, BDY]
        bf[b, BX], bf[b, BY] = x1, y1
        if x1 - radius <= 0 or y1 - radius <= 0 or x1 + radius >= w or y1 + radius >= h:
            bi[b, BACTIVE] = 0
            continue
        owner = bi[b, OWNER]
        low_x, high_x = (x0 - box, x1 + box) if x0 <= x1 else (x1 - box, x0 + box)
        low_y, high_y = (y0 - box, y1 + box) if y0 <= y1 else (y1 - box, y0 + box)
        victim = -1
        for r in range(icfg[I_ROBOTS]):
            if r != owner and ri[r, ALIVE] and low_x <= rf[r, X] <= high_x and low_y <= rf[r, Y] <= high_y:
                victim = _victim(rf, ri, team, b, bf, bi, cfg, icfg)
                break
        if victim >= 0:
            _bullet_hit_event(rf, ri, ai, af, dd, team, ev, comp, b, victim, bf, bi, deaths, cfg)
            continue
        for o in range(n):
            if bi[o, OWNER] != owner and bi[o, BACTIVE] and _segments_intersect(bf, b, o):
                bi[b, BACTIVE] = 0
                bi[o, BACTIVE] = 0
                bf[b, BX], bf[b, BY] = bf[b, BLAST_X], bf[b, BLAST_Y]
                bf[o, BX], bf[o, BY] = bf[o, BLAST_X], bf[o, BLAST_Y]
                break
    kept = 0
    for b in range(n):
        if bi[b, BACTIVE]:
            if kept != b:
                for field in range(N_BF):
                    bf[kept, field] = bf[b, field]
                for field in range(N_BI):
                    bi[kept, field] = bi[b, field]
            kept += 1
    ai[N_BULLETS] = kept


@kernel()
def _bullet_hit_event(rf, ri, ai, af, dd, team, ev, comp, b, victim, bf, bi, deaths, cfg) -> None:
    owner = bi[b, OWNER]
    bi[b, BACTIVE] = 0
    power = bf[b, BPOWER]
    damage = 4.0 * power + 2.0 * pymax(0.0, power - 1.0)
    scored = pymin(damage, rf[victim, ENERGY])
    _lose_energy(rf, ai, af, victim, damage, True, cfg)
    team_fire = team[owner] == team[victim]
    if not team_fire:
        dd[owner, victim] += scored
        rf[owner, BULLET_DAMAGE] += scored
    ev[owner, HITS] += 1
    ev[victim, HIT_BY] += 1
    if not team_fire:  # the paper's sub-task rewards, counted for the agents live this step
        if ri[owner, ACTIVE]:
            comp[owner, ATTACK] += 3.0
        if ri[victim, ACTIVE]:
            comp[victim, ATTACK] += -3.0
            comp[victim, EVADE] += -3.0
    if rf[victim, ENERGY] == 0.0 and ri[victim, ALIVE]:
        _kill(rf, ri, ai, victim, deaths)
        if not team_fire:
            rf[owner, BULLET_KILL] += _kill_bonus(dd, team, owner, victim, cfg[C_BULLET_KILL])
    if ri[owner, ALIVE]:
        rf[owner, ENERGY] += 3.0 * power


@kernel()
def _hit_wall(rf, ai, af, r, cfg) -> bool:
    half = cfg[C_HALF]
    min_x, min_y = half, half
    max_x, max_y = cfg[C_WIDTH] - half, cfg[C_HEIGHT] - half
    x, y = rf[r, X], rf[r, Y]
    adjust_x = min_x - x if x < min_x else (max_x - x if x > max_x else 0.0)
    adjust_y = min_y - y if y < min_y else (max_y - y if y > max_y else 0.0)
    if adjust_x == 0.0 and adjust_y == 0.0:
        return False
    heading = rf[r, HEADING]
    if heading % cfg[C_HALF_PI] != 0:
        tan_heading = math.tan(heading)
        if adjust_x == 0.0:
            adjust_x = adjust_y * tan_heading
        elif adjust_y == 0.0 or abs(adjust_x / tan_heading) > abs(adjust_y):
            adjust_y = adjust_x / tan_heading
        elif abs(adjust_y * tan_heading) > abs(adjust_x):
            adjust_x = adjust_y * tan_heading
    rf[r, X] = pymin(pymax(x + adjust_x, min_x), max_x)
    rf[r, Y] = pymin(pymax(y + adjust_y, min_y), max_y)
    velocity = rf[r, VEL]
    _lose_energy(rf, ai, af, r, pymax(abs(velocity) / 2.0 - 1.0, 0.0), False, cfg)
    rf[r, DIST] = 0.0
    rf[r, VEL] = 0.0
    return True


@kernel()
def _hit_robots(rf, ri, ai, af, dd, team, ev, comp, r, deaths, cfg, icfg) -> None:
    size, two_pi, pi = cfg[C_SIZE], cfg[C_TWO_PI], math.pi
    ri[r, IN_COLLISION] = 0
    for o in range(icfg[I_ROBOTS]):
        if o == r or not ri[o, ALIVE] or abs(rf[o, X] - rf[r, X]) >= size or abs(rf[o, Y] - rf[r, Y]) >= size:
            continue
        bearing = normal_relative(math.atan2(rf[o, X] - rf[r, X], rf[o, Y] - rf[r, Y]) - rf[r, HEADING], two_pi, pi)
        ahead = -pi / 2 < bearing < pi / 2
        velocity = rf[r, VEL]
        if not ((velocity > 0 and ahead) or (velocity < 0 and not ahead)):
            continue
        ri[r, IN_COLLISION] = 1
        rf[r, X] -= velocity * math.sin(rf[r, HEADING])
        rf[r, Y] -= velocity * math.cos(rf[r, HEADING])
        rf[r, VEL] = 0.0
        rf[r, DIST] = 0.0
        team_fire = team[r] == team[o]
        ev[r, RAMS] += 1
        ev[o, RAMMED_BY] += 1
        if not team_fire:
            for k in (r, o):
                if ri[k, ACTIVE]:
                    comp[k, AVOID] += -2.0
        if team_fire and not icfg[I_FRIENDLY_FIRE]:
            continue
        if not team_fire:
            dd[r, o] += cfg[C_HIT_DAMAGE]
            rf[r, RAM_DAMAGE] += cfg[C_HIT_BONUS]
        _lose_energy(rf, ai, af, r, cfg[C_HIT_DAMAGE], True, cfg)
        _lose_energy(rf, ai, af, o, cfg[C_HIT_DAMAGE], True, cfg)
        if rf[o, ENERGY] == 0.0 and ri[o, ALIVE]:
            _kill(rf, ri, ai, o, deaths)
            if not team_fire:
                rf[r, RAM_KILL] += _kill_bonus(dd, team, r, o, cfg[C_RAM_KILL])


@kernel(inline="always")
def _may_touch(rf, ri, r, cfg, icfg) -> bool:
    half, reach = cfg[C_HALF] + 1.0, cfg[C_SIZE] + 1.0
    x, y = rf[r, X], rf[r, Y]
    if x - half <= 0 or y - half <= 0 or x + half >= cfg[C_WIDTH] or y + half >= cfg[C_HEIGHT]:
        return True
    for o in range(icfg[I_ROBOTS]):
        if o != r and ri[o, ALIVE] and abs(rf[o, X] - x) <= reach and abs(rf[o, Y] - y) <= reach:
            return True
    return False


@kernel(inline="always")
def _advance(rf, ri, r, cfg) -> None:
    distance = rf[r, DIST]
    stopped = distance == 0.0 and rf[r, VEL] == 0.0
    velocity = 0.0 if stopped else new_velocity(rf[r, VEL], distance, cfg)
    rf[r, VEL] = velocity
    if abs(velocity) < NEAR_DELTA and ri[r, OVER_DRIVING]:
        distance = 0.0
        ri[r, OVER_DRIVING] = 0
    if distance * velocity >= 0:
        ri[r, OVER_DRIVING] = 1 if distance_to_stop(velocity, cfg) > abs(distance) else 0
    rf[r, DIST] = distance - velocity
    if velocity != 0.0:
        rf[r, X] += velocity * math.sin(rf[r, HEADING])
        rf[r, Y] += velocity * math.cos(rf[r, HEADING])


@kernel(inline="always")
def _move(rf, ri, ai, af, dd, team, ev, comp, r, deaths, cfg, icfg) -> None:
    two_pi = cfg[C_TWO_PI]
    rf[r, HEAT] = pymax(0.0, rf[r, HEAT] - cfg[C_COOLING])
    remaining = rf[r, TURN]
    if not ri[r, IN_COLLISION] and remaining != 0.0:
        rate = turn_rate(rf[r, VEL], cfg)
        step = pymax(-rate, pymin(rate, remaining))
        rf[r, HEADING] = normal_absolute(rf[r, HEADING] + step, two_pi)
        rf[r, GUN] = normal_absolute(rf[r, GUN] + step, two_pi)
        rf[r, TURN] = remaining - step
    remaining = rf[r, GUN_TURN]
    if remaining != 0.0:
        rate = cfg[C_GUN_RATE]
        step = pymax(-rate, pymin(rate, remaining))
        rf[r, GUN] = normal_absolute(rf[r, GUN] + step, two_pi)
        rf[r, GUN_TURN] = remaining - step
    _advance(rf, ri, r, cfg)
    if not _may_touch(rf, ri, r, cfg, icfg):
        ri[r, IN_COLLISION] = 0
        return
    _hit_wall(rf, ai, af, r, cfg)
    _hit_robots(rf, ri, ai, af, dd, team, ev, comp, r, deaths, cfg, icfg)


@kernel(inline="always")
def _update_robots(rf, ri, ai, af, dd, team, ev, comp, rng, order, deaths, cfg, icfg) -> None:
    zap = cfg[C_ZAP] if ai[INACTIVE_TURNS] > icfg[I_INACTIVITY_TIME] else 0.0
    n = icfg[I_ROBOTS]
    if n >= 2:
        shuffle(rng, order, n)
    else:
        order[0] = 0
    for k in range(n):
        r = order[k]
        if ri[r, ALIVE]:
            _move(rf, ri, ai, af, dd, team, ev, comp, r, deaths, cfg, icfg)
            if zap and ri[r, ALIVE]:
                if rf[r, ENERGY] == 0.0:
                    _kill(rf, ri, ai, r, deaths)
                    continue
                rf[r, ENERGY] -= zap
                if rf[r, ENERGY] < 0.1:
                    rf[r, ENERGY] = 0.0
                    rf[r, DIST] = 0.0
                    rf[r, TURN] = 0.0


@kernel(inline="always")
def _tick(rf, ri, ai, af, bf, bi, dd, team, team_size, ev, comp, rng, order, deaths, cfg, icfg) -> None:
    _fire(rf, ri, ai, af, bf, bi, cfg, icfg)
    first_death = ai[DEATHS]
    _update_bullets(rf, ri, ai, af, bf, bi, dd, team, ev, comp, rng, order, deaths, cfg, icfg)
    _update_robots(rf, ri, ai, af, dd, team, ev, comp, rng, order, deaths, cfg, icfg)
    died = ai[DEATHS] - first_death
    if died > 0 or not ai[CONTESTED]:
        if died >= 2:
            shuffle(rng, order, died)
        n = icfg[I_ROBOTS]
        for k in range(died):
            dead = deaths[first_death + k]
            for r in range(n):
                if ri[r, ALIVE] and team[r] != team[dead]:
                    rf[r, SURVIVAL] += cfg[C_SURVIVAL]
        alive_blue = alive_red = False
        for r in range(n):
            if ri[r, ALIVE]:
                if team[r] == 0:
                    alive_blue = True
                else:
                    alive_red = True
        ai[CONTESTED] = 1 if (alive_blue and alive_red) else 0
        if not ai[CONTESTED]:
            ai[OVER] = 1
            ai[WINNER] = 0 if alive_blue else (1 if alive_red else -1)
            for r in range(n):
                if ri[r, ALIVE]:
                    enemies = n - team_size[team[r]]
                    rf[r, LAST_SURVIVOR] += cfg[C_LAST_SURVIVOR] * enemies
    ai[INACTIVE_TURNS] += 1
    ai[TIME] += 1


# -- the env's step ----------------------------------------------------------------------------------
@kernel(inline="always")
def _body_turn_this_tick(rf, ri, r, cfg) -> float:
    if ri[r, IN_COLLISION] or rf[r, TURN] == 0.0:
        return 0.0
    rate = turn_rate(rf[r, VEL], cfg)
    return pymax(-rate, pymin(rate, rf[r, TURN]))


@kernel(inline="always")
def _nearest_enemy(rf, ri, enemies, n_enemies, r, live_only) -> int:
    best, best_d2 = -1, math.inf
    for k in range(n_enemies[r]):
        o = enemies[r, k]
        if live_only and not ri[o, ALIVE]:
            continue
        dx, dy = rf[o, X] - rf[r, X], rf[o, Y] - rf[r, Y]
        d2 = dx * dx + dy * dy
        if d2 < best_d2:
            best, best_d2 = o, d2
    return best


@kernel(inline="always")
def _run_gunners(rf, ri, paper_act, enemies, n_enemies, cfg, icfg) -> None:
    two_pi, pi, half = cfg[C_TWO_PI], math.pi, cfg[C_HALF]
    for r in range(icfg[I_ROBOTS]):
        if paper_act[r] == HOLDING:  # v1's hold_fire: the gun stays still, no shot
            rf[r, GUN_TURN] = 0.0
            rf[r, FIRE] = 0.0
            continue
        if not ri[r, ALIVE] or rf[r, ENERGY] == 0.0 or not paper_act[r]:
            continue
        if n_enemies[r] == 1:
            target = enemies[r, 0] if ri[enemies[r, 0], ALIVE] else -1
        else:
            target = _nearest_enemy(rf, ri, enemies, n_enemies, r, True)
        if target < 0:
            rf[r, GUN_TURN] = 0.0
            continue
        dx, dy = rf[target, X] - rf[r, X], rf[target, Y] - rf[r, Y]
        error = normal_relative(math.atan2(dx, dy) - rf[r, GUN], two_pi, pi)
        rf[r, GUN_TURN] = error - _body_turn_this_tick(rf, ri, r, cfg)
        if rf[r, HEAT] != 0.0:  # the distance only matters to a cool gun
            continue
        distance = hypot(dx, dy)
        if abs(error) <= math.atan2(half, pymax(distance, 1.0)):
            rf[r, FIRE] = 3.0 if distance < 200 else 2.0 if distance < 400 else 1.0


@kernel(inline="always")
def _command(rf, r, action, paper_act, cfg, version) -> None:
    if paper_act[r]:
        body = action + 1
    elif version == 1:
        rest, fire = divmod(action, N_FIRE)
        body, gun = divmod(rest, N_GUN_V1)
        rf[r, GUN_TURN] = cfg[C_GUN_TURNS + gun]
        rf[r, FIRE] = FIRE_POWERS[fire]
    else:
        rest, fire = divmod(action, N_FIRE)
        body, gun = divmod(rest, N_GUN)
        rate = cfg[C_GUN_RATE]
        rf[r, GUN_TURN] = 0.0 if gun == 0 else rate if gun == 1 else -rate
        rf[r, FIRE] = FIRE_POWERS[fire]
    if body == 1:
        rf[r, DIST], rf[r, TURN] = cfg[C_MOVE], 0.0
    elif body == 2:
        rf[r, DIST], rf[r, TURN] = -cfg[C_MOVE], 0.0
    elif body == 3:
        rf[r, DIST], rf[r, TURN] = 0.0, cfg[C_TURN_ANGLE]
    elif body == 4:
        rf[r, DIST], rf[r, TURN] = 0.0, -cfg[C_TURN_ANGLE]


@kernel()
def step_arenas(stepping, actions, rf, ri, ai, af, bf, bi, dd, team, team_size, paper_act, enemies, n_enemies,
                ev, comp, rewards, terminated, truncated, scores, rng, cfg, icfg, order, deaths) -> int:  # fmt: skip
    """One env step of every arena with ``stepping[n]``: commands, ``action_ticks`` ticks (with the paper's
    gunner before each), then rewards, scores, ends and the live agents. Returns the first arena in error, or -1.
    ``order`` (``max(robots, bullets) + 1`` int64) and ``deaths`` (``robots`` int64) are scratch."""
    n_robots = icfg[I_ROBOTS]
    failed = -1
    for n in range(stepping.size):
        if not stepping[n]:
            continue
        a_rf, a_ri, a_ai, a_af, a_ev, a_comp = rf[n], ri[n], ai[n], af[n], ev[n], comp[n]
        a_ev[:, :] = 0
        a_comp[:, :] = 0.0
        a_ai[DEATHS] = 0
        for r in range(n_robots):
            live = a_ri[r, ACTIVE] and a_ri[r, ALIVE]
            a_ri[r, SCORED] = 1 if live else 0
            a_rf[r, BEFORE] = total(a_rf[r]) if live else 0.0
            if live and a_rf[r, ENERGY] != 0.0 and actions[n, r] >= 0:  # not disabled
                _command(a_rf, r, actions[n, r], paper_act, cfg, icfg[I_VERSION])
        for _ in range(icfg[I_ACTION_TICKS]):
            if icfg[I_GUNNERS]:
                _run_gunners(a_rf, a_ri, paper_act, enemies, n_enemies, cfg, icfg)
            _tick(a_rf, a_ri, a_ai, a_af, bf[n], bi[n], dd[n], team, team_size, a_ev, a_comp, rng[n], order,
                  deaths, cfg, icfg)  # fmt: skip
            if a_ai[ERROR] and failed < 0:
                failed = n
            if a_ai[OVER]:
                break
        a_ai[CYCLES] += 1
        over = a_ai[OVER] != 0
        trunc = a_ai[CYCLES] >= icfg[I_MAX_CYCLES] and not over
        for r in range(n_robots):
            score = total(a_rf[r])
            scores[n, r] = score
            if not a_ri[r, ACTIVE]:
                rewards[n, r] = 0.0
                terminated[n, r] = False
                truncated[n, r] = False
                continue
            rewards[n, r] = score - a_rf[r, BEFORE] if a_ri[r, SCORED] else 0.0
            done = over or (not a_ri[r, ALIVE] and not icfg[I_KEEP_DEAD])
            terminated[n, r] = done
            truncated[n, r] = trunc
            if done or trunc:
                a_ri[r, ACTIVE] = 0
    return failed


# -- observations --------------------------------------------------------------------------------------
_BIN_EDGE_MARGIN = 1e-9  # relative: sqrt(dx * dx + dy * dy) is within 3e-16 of the correctly rounded hypot
_SAFE_SQUARE = 1e-200  # above it, no square or sum is subnormal and that bound holds


@kernel(inline="always")
def distance_bin(dx: float, dy: float) -> int:
    """The paper state's distance bin, ``min(19, int(math.hypot(dx, dy) // 50.0))``, exactly: from a plain
    ``sqrt`` (a few times cheaper than :func:`hypot`) wherever no bin edge lies within its error, else from
    :func:`hypot`."""
    squared = dx * dx + dy * dy
    if squared > _SAFE_SQUARE:
        distance = math.sqrt(squared)
        margin = distance * _BIN_EDGE_MARGIN
        below = math.floor(distance / 50.0)
        if below >= 19.0:
            if distance - 950.0 > margin:
                return 19
        elif distance - below * 50.0 > margin and (below + 1.0) * 50.0 - distance > margin:
            return int(below)
    return min(19, int(hypot(dx, dy) // 50.0))


_QUARTER_EDGE_MARGIN = 1e-12  # absolute, on angles in [0, 2 pi): far above the rounding of x / width


@kernel(inline="always")
def quarter(angle: float, two_pi: float) -> int:
    """The paper state's heading or bearing bin, ``int(((angle + w / 2) % two_pi) // w) % 4`` with
    ``w = two_pi / 4``, exactly: from ``floor(x / w)`` where no bin edge is within its rounding, else from
    Python's floor division (numba's is an ``fmod`` call)."""
    width = two_pi / 4
    x = python_mod(angle + width / 2, two_pi)
    below = math.floor(x / width)
    rest = x - below * width
    if _QUARTER_EDGE_MARGIN < rest < width - _QUARTER_EDGE_MARGIN:
        return int(below) % 4
    return int(x // width) % 4


@kernel(inline="always")
def _encode_paper(heading: float, bearing: float, d_bin: int, two_pi: float) -> int:
    return (quarter(heading, two_pi) * 4 + quarter(bearing, two_pi)) * 20 + d_bin


@kernel(inline="always")
def _paper_state(a_rf, a_ri, enemies, n_enemies, r, two_pi) -> int:
    """The env's ``_observe_paper``: the nearest living enemy (else the nearest), binned."""
    if n_enemies[r] == 1:
        target = enemies[r, 0]
    else:
        target = _nearest_enemy(a_rf, a_ri, enemies, n_enemies, r, True)
        if target < 0:
            target = _nearest_enemy(a_rf, a_ri, enemies, n_enemies, r, False)
    heading = a_rf[r, HEADING]
    dx, dy = a_rf[target, X] - a_rf[r, X], a_rf[target, Y] - a_rf[r, Y]
    return _encode_paper(heading, math.atan2(dx, dy) - heading, distance_bin(dx, dy), two_pi)


@kernel(inline="always")
def _own_fields(out, a_rf, r, w, h, cfg) -> None:
    """The first 9 floats of a vector observation, v0's and v1's alike: the robot's own state."""
    heading = a_rf[r, HEADING]
    gun = a_rf[r, GUN] - heading
    out[0] = 2 * a_rf[r, X] / w - 1
    out[1] = 2 * a_rf[r, Y] / h - 1
    out[2] = math.sin(heading)
    out[3] = math.cos(heading)
    out[4] = a_rf[r, VEL] / cfg[C_MAX_VEL]
    out[5] = a_rf[r, ENERGY] / cfg[C_INITIAL_ENERGY]
    out[6] = a_rf[r, HEAT] / cfg[C_INITIAL_HEAT]
    out[7] = math.sin(gun)
    out[8] = math.cos(gun)


@kernel(inline="always")
def _observed_without_vector(n, r, a_rf, a_ri, paper_obs, enemies, n_enemies, paper_out, vector_out, icfg,
                             two_pi) -> bool:  # fmt: skip
    """Robot ``r``'s observation where it is not a vector to compute: a dead robot kept by
    ``dead_agents="keep"`` sees 0 or zeros (one that just died sees where it fell), a paper-observing robot its
    state. True where it was written."""
    if not a_ri[r, ALIVE] and icfg[I_KEEP_DEAD]:
        if paper_obs[r]:
            paper_out[n, r] = 0
        else:
            vector_out[n, r, :] = 0.0
        return True
    if paper_obs[r]:
        paper_out[n, r] = _paper_state(a_rf, a_ri, enemies, n_enemies, r, two_pi)
        return True
    return False


@kernel()
def observe(observing, rf, ri, paper_obs, enemies, n_enemies, slots, paper_out, vector_out, cfg, icfg) -> None:
    """Every robot's observation in every arena with ``observing[n]``: the env's ``_observe_paper`` and
    ``_observe_vector``; a dead robot kept by ``dead_agents="keep"`` sees 0 or zeros."""
    two_pi, w, h = cfg[C_TWO_PI], cfg[C_WIDTH], cfg[C_HEIGHT]
    for n in range(observing.size):
        if not observing[n]:
            continue
        a_rf, a_ri = rf[n], ri[n]
        for r in range(icfg[I_ROBOTS]):
            if _observed_without_vector(n, r, a_rf, a_ri, paper_obs, enemies, n_enemies, paper_out, vector_out, icfg,
                                        two_pi):  # fmt: skip
                continue
            me_x, me_y, heading = a_rf[r, X], a_rf[r, Y], a_rf[r, HEADING]
            out = vector_out[n, r]
            _own_fields(out, a_rf, r, w, h, cfg)
            at = 9
            for k in range(n_enemies[r]):
                o = enemies[r, k]
                if not a_ri[o, ALIVE]:
                    out[at : at + 8] = 0.0
                    at += 8
                    continue
                dx, dy = a_rf[o, X] - me_x, a_rf[o, Y] - me_y
                bearing = math.atan2(dx, dy) - heading
                relative = a_rf[o, HEADING] - heading
                out[at] = math.sin(bearing)
                out[at + 1] = math.cos(bearing)
                out[at + 2] = hypot(dx, dy) / cfg[C_DIAGONAL]
                out[at + 3] = math.sin(relative)
                out[at + 4] = math.cos(relative)
                out[at + 5] = a_rf[o, VEL] / cfg[C_MAX_VEL]
                out[at + 6] = a_rf[o, ENERGY] / cfg[C_INITIAL_ENERGY]
                out[at + 7] = 1.0
                at += 8
            out[at : 9 + 8 * slots] = 0.0


@kernel()
def observe_v1(observing, rf, ri, paper_obs, team, enemies, n_enemies, paper_out, vector_out, cfg, icfg, order,
               distance) -> None:  # fmt: skip
    """v1's observations (``TankArenaEnvV1._observe_vector``): the own fields, then a block per other robot,
    the living nearest first (ties by index), then the dead by index; paper observations as v0's.
    ``order`` (int64) and ``distance`` (float64), ``robots`` long, are scratch."""
    two_pi, w, h, n_robots = cfg[C_TWO_PI], cfg[C_WIDTH], cfg[C_HEIGHT], icfg[I_ROBOTS]
    for n in range(observing.size):
        if not observing[n]:
            continue
        a_rf, a_ri = rf[n], ri[n]
        for r in range(n_robots):
            if _observed_without_vector(n, r, a_rf, a_ri, paper_obs, enemies, n_enemies, paper_out, vector_out, icfg,
                                        two_pi):  # fmt: skip
                continue
            me_x, me_y, heading = a_rf[r, X], a_rf[r, Y], a_rf[r, HEADING]
            out = vector_out[n, r]
            _own_fields(out, a_rf, r, w, h, cfg)
            living = 0
            for o in range(n_robots):  # the living by (distance, index): an insertion sort, stable in index
                if o == r:
                    continue
                distance[o] = hypot(a_rf[o, X] - me_x, a_rf[o, Y] - me_y)
                if not a_ri[o, ALIVE]:
                    continue
                j = living
                while j > 0 and distance[order[j - 1]] > distance[o]:
                    order[j] = order[j - 1]
                    j -= 1
                order[j] = o
                living += 1
            count = living
            for o in range(n_robots):
                if o != r and not a_ri[o, ALIVE]:
                    order[count] = o
                    count += 1
            at = 9
            for k in range(count):
                o = order[k]
                out[at : at + 12] = 0.0
                out[at] = 1.0
                out[at + 1] = 1.0 if team[o] != team[r] else 0.0
                if a_ri[o, ALIVE]:
                    dx, dy = a_rf[o, X] - me_x, a_rf[o, Y] - me_y
                    angle = math.atan2(dx, dy)
                    bearing, gun_bearing = angle - heading, angle - a_rf[r, GUN]
                    relative = a_rf[o, HEADING] - heading
                    out[at + 2] = 1.0
                    out[at + 3] = math.sin(bearing)
                    out[at + 4] = math.cos(bearing)
                    out[at + 5] = math.sin(gun_bearing)
                    out[at + 6] = math.cos(gun_bearing)
                    out[at + 7] = distance[o] / cfg[C_DIAGONAL]
                    out[at + 8] = math.sin(relative)
                    out[at + 9] = math.cos(relative)
                    out[at + 10] = a_rf[o, VEL] / cfg[C_MAX_VEL]
                    out[at + 11] = a_rf[o, ENERGY] / cfg[C_INITIAL_ENERGY]
                at += 12
            out[at:] = 0.0


@kernel()
def start_centres(indices: np.ndarray, rng: np.ndarray, low: np.ndarray, high: np.ndarray, out: np.ndarray) -> None:
    """The teams' centres of the arenas ``indices``: ``out[j, d] = rng.uniform(low[d], high[d])`` drawn in
    ``d`` order from arena ``indices[j]``'s stream (blue x, blue y, red x, red y), as numpy's
    ``Generator.uniform`` computes it (``low + (high - low) * random()``)."""
    for j in range(indices.size):
        row = rng[indices[j]]
        for d in range(low.size):
            out[j, d] = low[d] + (high[d] - low[d]) * next_double(row)


@kernel()
def fill_infos(
    live: np.ndarray, reset: np.ndarray, rf: np.ndarray, ri: np.ndarray, ai: np.ndarray, scores: np.ndarray,
    comp: np.ndarray, ev: np.ndarray, comp_out: np.ndarray, ev_out: np.ndarray, floats: np.ndarray,
    flags: np.ndarray,
) -> None:  # fmt: skip
    """Every robot's step infos in one pass, robot-major (``[robot, field, arena]``): the reward components
    and events (0 where the robot was not live, or its arena reset), the deaths so far (the last events
    column), energy and score (``floats``), and alive, disabled, masked action, live and reset (``flags``)."""
    n, robots = live.shape
    n_events = ev.shape[2]
    for r in range(robots):  # robot-major, arenas innermost: every output row is written in order
        for i in range(n):
            quiet = reset[i] or not live[i, r]
            for c in range(comp.shape[2]):
                comp_out[r, c, i] = 0.0 if quiet else comp[i, r, c]
            for e in range(n_events):
                ev_out[r, e, i] = 0 if quiet else ev[i, r, e]
            ev_out[r, n_events, i] = 0 if quiet or reset[i] else ai[i, DEATHS]
            energy = rf[i, r, ENERGY]
            alive = ri[i, r, ALIVE] != 0
            floats[r, 0, i] = energy
            floats[r, 1, i] = scores[i, r]
            flags[r, 0, i] = alive
            flags[r, 1, i] = alive and energy == 0.0
            flags[r, 2, i] = ri[i, r, MASKED] != 0 and (live[i, r] or reset[i])
            flags[r, 3, i] = live[i, r]
            flags[r, 4, i] = reset[i]
