# fullcycle_attacks: env decorators and the observation attack (issue 4).
