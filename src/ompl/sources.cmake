# Sources of the ompl area (paths relative to src/).
