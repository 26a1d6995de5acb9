"""The course page's own experiment: a linear torque policy hill-climbed on each reward."""
