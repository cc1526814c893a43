"""URL handlers that pyserial finds through `serial.protocol_handler_packages`."""
