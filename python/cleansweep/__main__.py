import sys

from cleansweep.cli import main

sys.exit(main())
