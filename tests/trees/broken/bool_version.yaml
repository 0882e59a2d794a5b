# expect: 3:8: unsupported format version True
# `pegbt: true` equals 1 in Python, but the version is the integer 1
pegbt: true
name: bool_version
root: {skill: Succeed}
