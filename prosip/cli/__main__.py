import sys

from prosip.cli import main

sys.exit(main())
