"""Worked examples of the assignment's four plug-ins (docs/assignment.md): copy one, edit it."""
