simulation:
  stop_when_complete: yes please
