simulation:
  hull_integrator: euler
