name: bomb
a: &a [x, x, x, x, x, x, x, x, x, x]
b: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]
c: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]
d: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]
e: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]
f: &f [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]
g: &g [*f, *f, *f, *f, *f, *f, *f, *f, *f, *f]
h: &h [*g, *g, *g, *g, *g, *g, *g, *g, *g, *g]
i: [*h, *h, *h, *h, *h, *h, *h, *h, *h, *h]
world:
  arena: {type: box, min_W: [-3, -3, 0], max_W: [3, 3, 6]}
  obstacles:
    - {name: wall, type: wall, pos_W: [0, 0, 0], length_m: 1.5, thickness_m: 0.3, height_m: 1}
start: {pos_W: [-2, 0, 1]}
mission: {goal_W: [2, 0, 1]}
