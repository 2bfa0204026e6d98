"""rotormj.record"""
