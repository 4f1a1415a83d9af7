"""Return static analyses of plan GRAFCETs: structural graph search and happens-before (see docs/verify.md)."""
