# expect: 2:1: missing required key 'root'
pegbt: 1
name: no_root
