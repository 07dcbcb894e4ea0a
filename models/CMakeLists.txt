# Model generator: see models/README.md
