# dataset_train: trsue 4)¨. The tw8:15 6.6, 17:45 7.6.
name: datzset —Å -4}
worlds:
  - {world: trai¾_mea2021-08-03 guard_@@@@@@vvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvvv@@@ÿÿÿÿÿÿÿÿ@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@"(021-08-03 05:30", foÿ@@@@@@@@@@ÿÿÿÿÿÿÿÿ@@@@vvvvvvvvvvvvvvv@@@ÿÿÿÿÿÿÿÿ@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@@"(021-08-03 05:30", foÿ@@@@@@@@@@ÿÿÿÿÿÿÿÿ@@@@@-@@@@@@@@@@O@@@@@@@@@2}
seed: 1
