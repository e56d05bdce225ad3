"""Aircraft ditching: 2D water entry, a fuselage under prescribed or free motion, the experiment's
signal processing (seed ch. 6-7)."""
