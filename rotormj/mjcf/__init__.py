"""rotormj.mjcf"""
