"""Subcommands of ``review-app``; each module has ``register(subparsers)``."""
