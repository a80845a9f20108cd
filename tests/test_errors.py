import pytest

from aemadm_arena import errors
from aemadm_arena.checkpoint import CheckpointError
from aemadm_arena.tournament import EntrantError, StoreError
from aemadm_arena.tournament.runner import WorkerError


@pytest.mark.parametrize(
    ("error", "builtin"),
    [
        (errors.ArgumentValueError, ValueError),
        (errors.ArgumentTypeError, TypeError),
        (errors.MissingExtraError, ImportError),
        (errors.MissingFileError, FileNotFoundError),
        (errors.NotWritableError, PermissionError),
        (CheckpointError, ValueError),
        (StoreError, ValueError),
        (EntrantError, ValueError),
        (WorkerError, RuntimeError),
    ],
)
def test_each_error_is_the_packages_and_still_the_builtin_it_always_was(error, builtin):
    assert issubclass(error, errors.ArenaError) and issubclass(error, builtin)


def test_bad_input_raises_the_packages_error_naming_the_argument():
    from gymnasium import spaces

    import aemadm_arena.agents as agents

    with pytest.raises(errors.ArenaError, match="alpha"):
        agents.make("epsilon-greedy", spaces.Discrete(3), spaces.Discrete(2), alpha=2.0)
