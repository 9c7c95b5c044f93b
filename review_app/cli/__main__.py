"""``python -m review_app.cli``: the same as the ``review-app`` command."""

import sys

from review_app.cli import main

sys.exit(main())
