# Controller service: the per-joint neuro-adaptive PID core and its DDS node (issues 3, 4).
