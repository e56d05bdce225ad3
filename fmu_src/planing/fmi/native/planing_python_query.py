"""Describe this Python for the project's FMU binary (fmi2_python.c), one "key=value" a line:
its executable, version, home (the standard library's prefix), shared libpython, and the module
search path and site directories it has when started plainly.  Run isolated (python -I) by the
build (resources/python.txt) and by the binary for a Python named by PLANING_FMU_PYTHON."""
import os
import site
import sys
import sysconfig

libdir = sysconfig.get_config_var("LIBDIR") or ""
soname = sysconfig.get_config_var("INSTSONAME") or sysconfig.get_config_var("LDLIBRARY") or ""
print("executable=" + sys.executable)
print("version=%d.%d" % sys.version_info[:2])
print("home=" + sys.base_prefix)
if ".so" in soname and os.path.exists(os.path.join(libdir, soname)):
    print("libpython=" + os.path.join(libdir, soname))
for p in sys.path:
    if p:
        print("path=" + p)
for p in site.getsitepackages():
    print("sitedir=" + p)
