# fullcycle_lib: config (YAML -> typed structs), trajectory files, experiment runner, metrics.
