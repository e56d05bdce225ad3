"""The strip kernel's hydrodynamic stages: kinematics, section laws, sectional forces.

Importing the package registers every section law it ships, the wedge (``sections``) and the
fuselage's circle and Korobkin laws (``circle``), so ``section_law(name)`` finds each whichever
module was imported first.  A law's module imports ``sections`` (the registry), never the other
way: no import cycle.
"""
from . import circle as _circle, sections as _sections  # noqa: F401  (the laws register themselves)
