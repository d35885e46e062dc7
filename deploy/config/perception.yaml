peers:
  gateway: gateway:50051   # camera ids in PixelToRay requests are looked up here.
