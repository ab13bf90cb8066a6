# Sources of the city area (CityJSON, GeoJSON).
