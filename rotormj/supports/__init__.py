"""rotormj.supports"""
