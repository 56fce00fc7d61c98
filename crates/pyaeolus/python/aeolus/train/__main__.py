"""`python -m aeolus.train`: PPO on the Aeolus training scene."""

import sys

from .trainer import main

sys.exit(main())
