import sys

from aemadm_arena.cli import main

sys.exit(main())
