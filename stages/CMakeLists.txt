# filled as modules land
