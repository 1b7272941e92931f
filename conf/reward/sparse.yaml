# The unshaped game score only (catch good +1, miss good -1, catch bad -1).
terms: {}
