"""Hardware abstraction layer: the interface a driver talks to, and its backends."""
