"""The room that computes: the compiled strip model and everything it reads (layout, options, sections
and laws, forces, equations of motion, integrators, the sea's kernel side), the body files' parser,
the native runners.  It imports nothing of planing.fmi or planing.app."""
