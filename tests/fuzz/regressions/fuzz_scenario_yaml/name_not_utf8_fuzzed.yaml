# ed radius, 1.6 m tall.
name: moviÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿng_obstaÍcle_continues after the drone stÊrts 0, 0]}
mission: {goal_W: [2, 0, 1]}
dwa:
  swept_spacing_m: 5 #<
