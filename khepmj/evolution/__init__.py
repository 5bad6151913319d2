"""Evolution: the paper's GA over plain arrays, evaluation patterns, the hall of fame, the methods'
loop (coevolution) and run folders (runs)."""
