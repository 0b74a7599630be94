$ included with a continued, quoted name
GRID    1001    0       0.      1.      0.
GRID    1002    0       0.      2.      0.
