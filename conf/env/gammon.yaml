# Backgammon for TD-Gammon (orbcatch/backgammon/): the rules engine, no Gymnasium wrapper needed for self-play.
# python train.py env=gammon agent=gammon_td_lambda
family: backgammon
id: backgammon
start_position: null   # null: the opening; or 26 ints seen by White (who moves first): [Black's bar, points 1..24
                       # (+ White, - Black; White moves 24 -> 1), White's bar], e.g. a bear-off race
