"""rotormj.rotor"""
