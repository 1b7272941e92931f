"""Student-style plug-ins living outside the package, used by the tests through `_target_`."""
