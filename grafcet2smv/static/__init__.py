"""Return static analyses of plan GRAFCETs: structural search, happens-before (docs/verify.md)."""
