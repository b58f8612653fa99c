import sys

from oceanchat.cli import main

sys.exit(main())
