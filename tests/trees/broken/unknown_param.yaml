# expect: 4:28: Wait: unknown parameter 'duraton' (did you mean 'duration'?)
pegbt: 1
name: typo
root: {skill: Wait, with: {duraton: "1 s"}}
