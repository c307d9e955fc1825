# Two rooms joined by two doorways through a 0.15 m wall (vgnav's own format): a test map for replanning.
name: two doors
free_space:
  exterior: [[0, 0], [5, 0], [5, 0.8], [5.15, 0.8], [5.15, 0], [10.15, 0], [10.15, 4], [5.15, 4], [5.15, 3.2],
             [5, 3.2], [5, 4], [0, 4]]
  holes:
    - [[5, 1.7], [5.15, 1.7], [5.15, 2.3], [5, 2.3]]   # the wall between the two doorways
doorways:
  - {name: D1, posts: [[5, 0.8], [5, 1.7]]}
  - {name: D2, posts: [[5, 2.3], [5, 3.2]]}
