"""The machinery that makes the core's equations fast without changing a bit of their results:
four doubles as one value (`lanes`), four-wide array loops (`arrays`), glibc's exp, sin and cos
inlined (`libm`), and array views without reference counting (`borrow`)."""
