"""rotormj.sim"""
