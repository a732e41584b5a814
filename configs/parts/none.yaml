# No attack.
attacks: []
