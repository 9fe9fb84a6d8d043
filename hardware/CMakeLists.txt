# Hardware backends (filled in by the hardware work): MEGA-DCS (libdc1394), UVC stereo (OpenCV),
# TrackerPod (libusb), PTU-D46 (serial).
