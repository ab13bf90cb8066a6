# Sources of the bench area (paths relative to src/).
