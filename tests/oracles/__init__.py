"""Independent semi-analytical reference solutions used as test oracles."""
