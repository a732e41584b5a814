# Thin mains: parse CLI11 flags, load the config, call lib.
