# evolution: the GA, the tasks (where sim and controller meet), schedules, evaluators, checkpoints.
