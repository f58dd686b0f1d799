a:
  b: 1.5
list: [1, 2]
name: x
