# Reward attack (paper Eq. 8): r_max tracked within each episode, as the paper states.
attacks:
  - {type: reward, eps: 0.2, scope: episode}   # eps 0.2: docs/authors-code.md §4.3
