# Sources of the search area (paths relative to src/).
