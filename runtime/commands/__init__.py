"""The subcommands of ``stagefight``, one module each, each with ``register(subparsers)``."""
