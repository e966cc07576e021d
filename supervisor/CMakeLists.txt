# Supervisor: scenarios, recording, metrics, figures, the launcher (issues 3, 4).
