vehicle:
  mas: 80
