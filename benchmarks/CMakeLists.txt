# Google Benchmark binaries (speed is measured here, never asserted in tests).
