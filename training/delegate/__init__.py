"""The learned delegate: which SG the sub-solver should get, from the SGs' trial history."""
