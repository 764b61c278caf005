# F_global (paper Table IV): a global observation-quality map instead of history inference.
frontier:
  mode: global
