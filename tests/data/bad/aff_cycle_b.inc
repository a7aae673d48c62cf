i 0 aff_cycle_a.aff
