<?xml version="1.0"?>
<opencv_storage>
<image_width>640</image_width>
<image_height>480</image_height>
<M1 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    560. 0. 318. 0. 563. 242. 0. 0. 1.</data></M1>
<D1 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>5</cols>
  <dt>d</dt>
  <data>
    -1.2000000000000000e-01 5.0000000000000003e-02
    1.0000000000000000e-03 -8.0000000000000004e-04 0.</data></D1>
<M2 type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    548. 0. 325. 0. 550. 236. 0. 0. 1.</data></M2>
<D2 type_id="opencv-matrix">
  <rows>1</rows>
  <cols>4</cols>
  <dt>d</dt>
  <data>
    -1.0000000000000001e-01 2.9999999999999999e-02
    -5.9999999999999995e-04 1.1000000000000001e-03</data></D2>
<R type_id="opencv-matrix">
  <rows>3</rows>
  <cols>3</cols>
  <dt>d</dt>
  <data>
    9.9992350107736894e-01 -3.0239151627159395e-03
    -1.1993662087355611e-02 2.9759158387121054e-03
    9.9998750017604066e-01 -4.0178870807868021e-03
    1.2005661918356569e-02 3.9818875877839256e-03 9.9992000112666024e-01</data></R>
<T type_id="opencv-matrix">
  <rows>3</rows>
  <cols>1</cols>
  <dt>d</dt>
  <data>
    -90. 5.9999999999999998e-01 1.2000000000000000e+00</data></T>
</opencv_storage>
