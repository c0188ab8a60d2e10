depth:
  width: 2147483647
  height: 2147483647
  cx: 1e300
