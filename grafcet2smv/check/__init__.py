"""Model checking: verdict values, the Checker protocol, the backend registry and backends."""
