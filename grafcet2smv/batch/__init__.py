"""Verifying many plans: discovery, sharding, the result cache, changed plans, worker processes."""
