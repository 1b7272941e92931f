# TD-Gammon (Tesauro 1992/1995): TD(lambda) self-play, MLP 198 raw inputs -> hidden sigmoid -> P(White wins)
family: orbcatch.backgammon.spec.SPEC
name: td_gammon
hidden: 40          # TD-Gammon 0.0 had 40 (the slide's table: 40 and 80)
alpha: 0.1          # TD step size
lambda_: 0.7        # eligibility-trace decay
games: 2000         # self-play games
eval_every: 500     # evaluate after this many games (and at 0 and the end)
eval_games: 200     # per opponent: 100 dice seeds x 2 colours (eval.seed, eval.seed + 1, ...)
opponents: [random, heuristic]
