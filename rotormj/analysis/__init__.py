"""Linear analyses on any assembled LinearSystem: modal, Campbell, FRF, unbalance."""
