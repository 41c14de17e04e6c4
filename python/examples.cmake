# The Python forms of the C++ examples (examples/python/*.py): each runs its C++ program (built
# in this tree) and fails unless its numbers equal the program's summary rows. Included by
# python/CMakeLists.txt (which defines _slosh_py_env).
