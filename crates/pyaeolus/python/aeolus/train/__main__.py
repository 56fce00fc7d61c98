"""`python -m aeolus.train`: PPO on the Aeolus training scene."""

import sys

from .cli import main

sys.exit(main())
