name: untyped
estimators:
  - {name: paper, type: paper}
  - {name: mahony6, typ: mahony6}
