procedural: 5
