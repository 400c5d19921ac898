<scene version="3.0.0">
    <include filename="inc/self.xml"/>
</scene>
